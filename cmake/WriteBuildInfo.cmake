# Run at every build (mc/CMakeLists.txt), not only at configure time: a store, a checkpoint and
# --version name the revision of the tree actually built, and a checkpoint of another build is never
# resumed as this one's. BuildInfo.h is rewritten only when its text changes (configure_file keeps an
# unchanged file), so an unchanged tree recompiles nothing.
# Inputs: SOURCE_DIR, GIT_EXECUTABLE (may be empty), VERSION, INPUT, OUTPUT.
set(SGF_GIT_REVISION "unknown")
if(GIT_EXECUTABLE AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE SGF_GIT_REVISION
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT SGF_GIT_REVISION)
    set(SGF_GIT_REVISION "unknown")
  endif()
endif()
set(PROJECT_VERSION "${VERSION}")
configure_file("${INPUT}" "${OUTPUT}" @ONLY)
