#pragma once
/** @file
 * Whole-or-nothing file output: every file the project writes (CSV, JSON,
 * PNG, plots) goes through here, so an interrupted or failed run never
 * leaves a truncated file that looks complete.
 */
#include <string>

namespace flexfold {

/** Writes `text` to `path` atomically: to `path.tmp.<pid>.<serial>` first,
 * flushed and closed, then renamed over `path`. On any failure the
 * temporary file is removed, an earlier file at `path` is left untouched,
 * and std::runtime_error is thrown naming the file and the system's reason
 * (e.g. "No space left on device"). Safe to call from several threads. */
void writeFileAtomically(const std::string& path, const std::string& text);

/** A unique temporary name next to `path` (`path.tmp.<pid>.<serial>`), for
 * writers that produce the file themselves (a PNG encoder, a child process)
 * and then call commitTemporaryFile. */
std::string temporaryNameFor(const std::string& path);

/** Renames `tmp` over `path`; on failure removes `tmp` and throws
 * std::runtime_error naming both and the system's reason. */
void commitTemporaryFile(const std::string& tmp, const std::string& path);

}  // namespace flexfold
