pbrt_add_plugin(camera perspective SOURCES perspective.cpp)
pbrt_add_plugin(camera orthographic SOURCES orthographic.cpp)
pbrt_add_plugin(camera environment SOURCES environment.cpp)
