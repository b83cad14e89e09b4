# Writes OUT from IN with FOURPOP_CODE_VERSION = PROJECT_VERSION+`git describe --always --dirty
# --tags` of SOURCE_DIR, at BUILD time (run by the fourpop_code_version target in
# core/CMakeLists.txt), so a binary built from uncommitted changes says "-dirty" and one built
# after a commit names that commit, whenever CMake was last configured. OUT is replaced only when
# its text changes, so an unchanged version rebuilds nothing.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT describe)
  set(describe "unknown")
endif()
set(FOURPOP_CODE_VERSION "${PROJECT_VERSION}+${describe}")
configure_file(${IN} ${OUT}.new @ONLY)
file(COPY_FILE ${OUT}.new ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.new)
