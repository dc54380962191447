# Writes version.h from version.h.in with `git describe` of SOURCE_DIR, at
# build time, so the binary names the commit it was built from. Run with
#   cmake -DSOURCE_DIR=... -DINPUT=... -DOUTPUT=... -DBASE_VERSION=... -P GenerateVersion.cmake
set(JCSWEEP_VERSION_STRING "${BASE_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE _describe OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE _result)
  if(_result EQUAL 0 AND _describe)
    set(JCSWEEP_VERSION_STRING "${BASE_VERSION}+${_describe}")
  endif()
endif()
# configure_file leaves the file untouched when the text is unchanged, so
# nothing recompiles unless the version moved.
configure_file(${INPUT} ${OUTPUT} @ONLY)
