# Runs `${FDEM} ${ARGS}` in a fresh ${WORKDIR} and checks the exit status and that stdout+stderr
# match ${REGEX}. A failing run (EXPECT_RC != 0) must leave no results behind: nothing may be
# created under ${WORKDIR}/out. A run with `--output out` that should succeed must leave a
# parseable out/summary.json.
# With GEO (a gmsh .geo) and GMSH, the mesh is made first: ${WORKDIR}/mesh.msh.
file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
if(GEO)
  execute_process(COMMAND ${GMSH} -3 -format msh2 ${GEO} -o mesh.msh
                  WORKING_DIRECTORY "${WORKDIR}" RESULT_VARIABLE gmsh_rc OUTPUT_QUIET
                  ERROR_VARIABLE gmsh_err)
  if(NOT gmsh_rc EQUAL 0)
    message(FATAL_ERROR "gmsh failed on ${GEO}: ${gmsh_err}")
  endif()
endif()
execute_process(COMMAND ${FDEM} ${ARGS}
                WORKING_DIRECTORY "${WORKDIR}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(NOT "${rc}" STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "exit status ${rc}, expected ${EXPECT_RC}\n--- output:\n${all}")
endif()
if(NOT all MATCHES "${REGEX}")
  message(FATAL_ERROR "output does not match '${REGEX}'\n--- output:\n${all}")
endif()
if(NOT EXPECT_RC EQUAL 0)
  if(EXISTS "${WORKDIR}/out")
    message(FATAL_ERROR "a failed run left results behind in ${WORKDIR}/out")
  endif()
elseif(ARGS MATCHES "--output;out")
  if(NOT EXISTS "${WORKDIR}/out/summary.json")
    message(FATAL_ERROR "no out/summary.json written")
  endif()
  file(READ "${WORKDIR}/out/summary.json" summary)
  string(JSON kind ERROR_VARIABLE json_error TYPE "${summary}")
  if(json_error)
    message(FATAL_ERROR "out/summary.json is not valid JSON: ${json_error}")
  endif()
  file(GLOB leftovers "${WORKDIR}/out/*.tmp.*")
  if(leftovers)
    message(FATAL_ERROR "temporary files left behind: ${leftovers}")
  endif()
endif()
message(STATUS "ok: exit ${rc}, output matches '${REGEX}'")
