#pragma once

// The scene file's spelling of the quantities the engine names in its errors (InputError's
// {key}s): "joint.pitch" -> "Joint/pitch".

#include <string>

namespace fdem::input {

/// The entry a key of the engine stands for; empty for a key this table does not know (the
/// message then reads the key's plain name).
std::string entry_of_engine_key(const std::string& key);

} // namespace fdem::input
