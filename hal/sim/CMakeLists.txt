add_library(stiction_hal_sim sim_backend.cpp)
target_link_libraries(stiction_hal_sim PUBLIC stiction::hal stiction::plant)
stiction_warnings(stiction_hal_sim)
add_library(stiction::hal_sim ALIAS stiction_hal_sim)
