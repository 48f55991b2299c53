#pragma once
/** @file
 * Everything of a folding-wing scenario in one include: the wing file
 * (WingFile.h), time signals (TimeSignal.h), the scenario spec and its
 * reader (ScenarioSpec.h), the run (ScenarioRun.h) and its result
 * (ScenarioResult.h).
 */
#include "flexfold/wing/ScenarioResult.h"
#include "flexfold/wing/ScenarioRun.h"
#include "flexfold/wing/ScenarioSpec.h"
#include "flexfold/wing/TimeSignal.h"
#include "flexfold/wing/WingFile.h"
