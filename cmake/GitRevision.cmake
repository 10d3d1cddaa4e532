# The git revision baked into --version and every store. Falls back to "unknown" outside a checkout.
find_package(Git QUIET)
set(SGF_GIT_REVISION "unknown")
if(GIT_FOUND AND EXISTS "${CMAKE_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}" OUTPUT_VARIABLE SGF_GIT_REVISION
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT SGF_GIT_REVISION)
    set(SGF_GIT_REVISION "unknown")
  endif()
endif()
