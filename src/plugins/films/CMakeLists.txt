pbrt_add_plugin(film image SOURCES image.cpp)
pbrt_add_plugin(film film_noop SOURCES film_noop.cpp)
pbrt_add_plugin(film vismap SOURCES vismap.cpp)
pbrt_add_plugin(film hemicube_vismap SOURCES hemicube_vismap.cpp)
