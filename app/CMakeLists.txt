add_executable(tsunagi main.cpp)
target_link_libraries(tsunagi PRIVATE tsunagi_fluid tsunagi_dem tsunagi_coupling)
