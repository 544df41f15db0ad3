pbrt_add_plugin(integrator visibility SOURCES visibility.cpp)
