# `clearway replay` and the build a recording names, run as a user would:
#   - a copy of RECORDING whose header names another build is refused up front, naming both builds and
#     --any-build;
#   - with --any-build the same copy replays (this build recorded the drive, so every hash still matches)
#     and says it is replaying another build's drive;
#   - RECORDING cut after its first state hash line, with no end line (what a crash leaves), replays up
#     to that hash and says it was cut short.
#   -DEXE=clearway -DRECORDING=file.cwrec -DOUT=folder
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(READ ${RECORDING} text)
string(REGEX REPLACE "\"build\":\"[^\"]*\"" "\"build\":\"0123456789ab\"" other "${text}")
if(other STREQUAL text)
  message(FATAL_ERROR "${RECORDING}: no \"build\" field in its header")
endif()
file(WRITE ${OUT}/other.cwrec "${other}")
set(args --headless --resolution 160x90 --out ${OUT})

execute_process(COMMAND ${EXE} replay ${OUT}/other.cwrec ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "other.cwrec:1: recorded by build 0123456789ab, this is build [0-9a-f+]+: .*--any-build replays it anyway")
  message(FATAL_ERROR "another build's recording: exit ${rc}, expected a refusal naming both builds; got: ${out}${err}")
endif()

execute_process(COMMAND ${EXE} replay ${OUT}/other.cwrec --any-build ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "recorded by build 0123456789ab, this is build .*replaying it anyway"
   OR NOT out MATCHES "replayed, [1-9][0-9]* of [1-9][0-9]* state hashes match")
  message(FATAL_ERROR "--any-build: exit ${rc}; got: ${out}${err}")
endif()

# Cut after the first "h " line (a drive of any length has one after a second): the end line and any
# later steps are gone, as when the process died there.
string(FIND "${text}" "\nh " first)
if(first LESS 0)
  message(FATAL_ERROR "${RECORDING}: no state hash line")
endif()
math(EXPR from "${first} + 1")
string(SUBSTRING "${text}" ${from} -1 rest)
string(FIND "${rest}" "\n" eol)
math(EXPR keep "${from} + ${eol} + 1")
string(SUBSTRING "${text}" 0 ${keep} cut)
file(WRITE ${OUT}/cut.cwrec "${cut}")
execute_process(COMMAND ${EXE} replay ${OUT}/cut.cwrec ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "cut.cwrec: cut short \\(it has no end line after step [0-9]+ .*up to its last state hash"
   OR NOT out MATCHES "replayed, 1 of 1 state hashes match")
  message(FATAL_ERROR "a recording cut short: exit ${rc}; got: ${out}${err}")
endif()
message("${out}")
