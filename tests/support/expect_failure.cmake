# A negative control run by ctest: COMMAND (a ;-list) must exit non-zero AND print something matching EXPECT, so a
# check that stopped failing, or a run that failed for another reason (a crash, a missing device), is caught.
# cmake -DCOMMAND="prog;args" -DEXPECT=regex -P expect_failure.cmake
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REPLACE ";" " " shown "${COMMAND}")
if(rc EQUAL 0)
    message(FATAL_ERROR "negative control passed, but it must fail: ${shown}\n${out}\n${err}")
endif()
if(NOT "${out}\n${err}" MATCHES "${EXPECT}")
    message(FATAL_ERROR "negative control failed (exit ${rc}) without the expected '${EXPECT}': ${shown}\n${out}\n${err}")
endif()
message(STATUS "negative control failed as it must (exit ${rc}, output matches '${EXPECT}')")
