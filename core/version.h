#pragma once
// What the running binary is: the project version and the git commit it was built from.

namespace cipg {

/// The project version from CMakeLists.txt, e.g. "0.1.0".
const char* version();
/// `git describe --always --dirty` of the source tree at build time; "unknown" outside a checkout.
const char* git_commit();

}  // namespace cipg
