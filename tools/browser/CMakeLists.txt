# Headless Chromium over the DevTools pipe: the web page's system test and the video benchmark.
add_library(tritonz_cdp STATIC cdp_browser.cpp)
target_include_directories(tritonz_cdp PUBLIC .)
target_link_libraries(tritonz_cdp PRIVATE tritonz_warnings)
add_executable(tritonz-cdp cdp_main.cpp)
target_link_libraries(tritonz-cdp PRIVATE tritonz_cdp tritonz_warnings)
