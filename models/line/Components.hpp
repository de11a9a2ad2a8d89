#pragma once

// Every component kind's header, for code that builds lines of any kind (tests, benchmarks,
// tools); ComponentKinds.cpp registers the same list.
#include "models/cells/Workcell.hpp"
#include "models/equipment/Buffer.hpp"
#include "models/equipment/Conveyor.hpp"
#include "models/equipment/Sink.hpp"
#include "models/equipment/Source.hpp"
#include "models/equipment/Station.hpp"
#include "models/presets/BroccoliPicker.hpp"
#include "models/presets/KaleHarvester.hpp"
#include "models/presets/SeedlingTransplanter.hpp"
