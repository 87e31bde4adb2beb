# Layering: which include edges are allowed between the areas (a script over
# the source tree, no build needed).
add_test(NAME layering.include_rules
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.cmake)
