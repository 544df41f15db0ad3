pbrt_add_plugin(accelerator objectlist SOURCES objectlist.cpp)
pbrt_add_plugin(accelerator embree SOURCES embree.cpp LIBRARIES embree)
