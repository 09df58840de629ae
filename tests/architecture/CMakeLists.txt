# The libraries' one-way dependency rule (cmake/CheckLayers.cmake): the source tree keeps
# it, and a tree that breaks it (a post-processing file including a solver header) is
# refused, naming the file and the header.
add_test(NAME Architecture.LayersFollowTheRule
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake)
add_test(NAME Architecture.LayerViolationRefused
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/violation
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake)
set_tests_properties(Architecture.LayersFollowTheRule PROPERTIES LABELS unit)
set_tests_properties(Architecture.LayerViolationRefused PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "postproc/src/uses_solver.cpp: postproc includes dynstab/solver/fv_mesh.hpp \\(of solver\\)")
