// The libFuzzer entry point each target defines (libFuzzer, or replay_main.cpp, calls it once per input).
#pragma once

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
