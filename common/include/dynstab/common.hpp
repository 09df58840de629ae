// dynstab common: errors, checked case-file reading, atomic output, stage manifests.
//
// Every stage library depends on this one and on nothing upstream of it. Nothing here
// holds global state: a case file is read into a CaseFile value, each stage parses its
// own table of it into its own config struct.
#pragma once

#include "dynstab/errors.hpp"
#include "dynstab/case_file.hpp"
#include "dynstab/atomic_file.hpp"
#include "dynstab/manifest.hpp"
#include "dynstab/version.hpp"
