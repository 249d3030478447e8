#pragma once
// The ScienceMode1 codec moved to the RehaStim kind's folder; this name stays for the code
// outside devices/ that includes it by its old path.
#include "fesctl/devices/rehastim1/sm1_codec.hpp"
