# The installable library: `cmake --install` of the build into a scratch prefix, the out-of-tree
# example examples/rigid_wall configured against that prefix's fdem package (find_package(fdem)),
# built, and run on its scene (it checks its own physics and exits 1 when it fails).
# -DBUILD=<fdem build dir> -DSOURCE=<source dir> -DWORK=<scratch dir>
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok\n${out}")
endfunction()
step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
step("configure the example against the installed package"
     ${CMAKE_COMMAND} -S ${SOURCE}/examples/rigid_wall -B ${WORK}/example -G Ninja
     -DCMAKE_BUILD_TYPE=Release -Dfdem_DIR=${WORK}/prefix/lib/cmake/fdem)
step("build the example" ${CMAKE_COMMAND} --build ${WORK}/example)
step("run the example" ${WORK}/example/rigid_wall ${SOURCE}/examples/rigid_wall/rigid_wall.prm)
