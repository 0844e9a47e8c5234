// Fuzz target: `--set key=value` overrides (config/load.cpp apply_override, which reads the value
// as a TOML value and falls back to a bare string). Each line of the input is one --set argument;
// the whole input is also tried as a single argument, since a shell argument may hold newlines.
#include "fuzz_support.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace {

void load_with(const std::vector<std::string>& overrides) {
    cdem::fuzz::expect_config_outcome("--set", [&] {
        const cdem::RunSettings s =
            cdem::config::load_text("", "fuzz.toml", overrides, cdem::fuzz::shipped("cases"));
        cdem::fuzz::check_round_trip(s);
    });
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        // An empty line is not an argument: inputs may end with a newline.
        if (end > start)
            lines.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    load_with(lines);
    if (lines.size() > 1)
        load_with({text});
    return 0;
}
