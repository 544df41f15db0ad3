pbrt_add_plugin(renderer still_renderer SOURCES still_renderer.cpp)
