/* SPDX-License-Identifier: Apache-2.0 */
// The identity of the sources this program was built from (cmake/build_id.cmake writes it at
// every build): what an evidence record names (tools/scripts/evidence.py).
#pragma once

#include <nlohmann/json.hpp>

namespace imcbf::build {

struct Identity {
    const char* commit;        // full hash of HEAD when built ("unknown" outside a git checkout)
    bool clean;                // the work tree had no change against HEAD (untracked files included)
    const char* lib_tree;      // git tree id of lib/ as built (the work tree's content)
    const char* include_tree;  // git tree id of include/ as built
};

const Identity& identity();

// {"commit", "clean", "lib_tree", "include_tree"}
inline nlohmann::json identity_json()
{
    const Identity& id = identity();
    return {{"commit", id.commit}, {"clean", id.clean}, {"lib_tree", id.lib_tree}, {"include_tree", id.include_tree}};
}

}  // namespace imcbf::build
