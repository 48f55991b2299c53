#include "flexfold/io/ModelFile.h"

#include "io/internal/TomlRead.h"

namespace flexfold {

namespace {
PlateModelSpec readModelDocument(const toml::table& root, const std::string& fileName) {
    internal::TableReader top(root, fileName, "");
    top.checkKeys({"description", "planform", "material", "basis"});
    const std::string description = top.getFreeString("description", "");
    PlateModelSpec spec = internal::readPlateModelSpec(root, fileName, "");
    spec.description = description;
    return spec;
}
}  // namespace

PlateModelSpec loadPlateModelFile(const std::string& path) {
    return readModelDocument(internal::parseTomlFile(path), path);
}

PlateModelSpec parsePlateModelText(const std::string& text, const std::string& fileName) {
    return readModelDocument(internal::parseTomlString(text, fileName), fileName);
}

}  // namespace flexfold
