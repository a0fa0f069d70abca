file(GLOB cobuild_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cobuild_sim_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(cobuild_sim STATIC ${cobuild_sim_sources})
add_library(cobuild::sim ALIAS cobuild_sim)
target_include_directories(cobuild_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cobuild_sim PUBLIC cobuild::coord cobuild::physics cobuild::render
                                  PRIVATE tomlplusplus::tomlplusplus)
cobuild_target_settings(cobuild_sim)

add_executable(cobuild main.cpp)
target_link_libraries(cobuild PRIVATE cobuild::sim)
cobuild_target_settings(cobuild)
