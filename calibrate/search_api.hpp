#pragma once
// What the shared library aerobpm_search exports (calibrate/CMakeLists.txt says why it is a library of its own).
#define AEROBPM_SEARCH_API __attribute__((visibility("default")))
