# Included by the check_*.cmake scripts: runs `${FDEM} run ${SCENE} --output out --quiet ${ARGS}`
# in a fresh ${WORKDIR}, fails on a non-zero exit with its output, and reads out/summary.json
# into `summary`.
file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
execute_process(COMMAND ${FDEM} run ${SCENE} --output out --quiet ${ARGS}
                WORKING_DIRECTORY "${WORKDIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fdem run exited ${rc}\n${out}${err}")
endif()
message(STATUS "${out}")
file(READ "${WORKDIR}/out/summary.json" summary)
