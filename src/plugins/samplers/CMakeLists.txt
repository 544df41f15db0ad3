pbrt_add_plugin(sampler random SOURCES random.cpp)
pbrt_add_plugin(sampler stratified SOURCES stratified.cpp)
pbrt_add_plugin(sampler hemicube_sampler SOURCES hemicube_sampler.cpp)
