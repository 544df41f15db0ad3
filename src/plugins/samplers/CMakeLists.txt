pbrt_add_plugin(sampler random SOURCES random.cpp)
pbrt_add_plugin(sampler stratified SOURCES stratified.cpp)
pbrt_add_plugin(sampler hemicube_sampler SOURCES hemicube_sampler.cpp)

# One low-discrepancy sampler under pbrt's names: the definitions pick the name and its default
# samples per pixel (pbrt-v2's lowdiscrepancy: 4; pbrt-v3/v4: 16).
foreach(entry lowdiscrepancy:4 halton:16 sobol:16 zsobol:16)
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 name)
  list(GET entry 1 pixelsamples)
  pbrt_add_plugin(sampler ${name} SOURCES lowdiscrepancy.cpp)
  target_compile_definitions(pbrt_sampler_${name} PRIVATE
    PBRT_LD_SAMPLER_NAME="${name}" PBRT_LD_SAMPLER_PIXELSAMPLES=${pixelsamples})
endforeach()
