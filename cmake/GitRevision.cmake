# The git revision baked into --version and every store: found here, and written by
# cmake/WriteBuildInfo.cmake at every build (mc/CMakeLists.txt). "unknown" outside a checkout.
find_package(Git QUIET)
