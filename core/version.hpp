#pragma once
// Which hvi this is: the project version and `git describe` of the tree it
// was built from (cmake/write_version.cmake), e.g. "0.1.0 (git ab8e8aa-dirty)".
// `hvi --version` prints it and every JSON output records it.
namespace hvi {
const char* build_version();
}  // namespace hvi
