pbrt_add_plugin(film image SOURCES image.cpp)
