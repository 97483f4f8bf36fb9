// An output folder checked before any work, so that a run that could not write its
// results fails at once, naming the folder, rather than after minutes of work.
#pragma once

#include <string>

namespace facsimile::io {

// Refuses (InputError, one line naming it after `option`) an output folder that
// cannot be made or written: a file in its place, or no writable folder to make it
// in. Makes nothing.
void checkOutputFolder(const std::string& folder, const std::string& option = "-o");

}  // namespace facsimile::io
