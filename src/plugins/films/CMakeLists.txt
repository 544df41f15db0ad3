pbrt_add_plugin(film image SOURCES image.cpp)
pbrt_add_plugin(film film_noop SOURCES film_noop.cpp)
pbrt_add_plugin(film vismap SOURCES vismap.cpp)
pbrt_add_plugin(film hemicube_vismap SOURCES hemicube_vismap.cpp)
# pbrt-v4's name for the same film, with its defaults and parameters.
pbrt_add_plugin(film rgb SOURCES image.cpp)
target_compile_definitions(pbrt_film_rgb PRIVATE PBRT_RGB_FILM)
