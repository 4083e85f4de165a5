// src/cmd/main.cpp: the qjulia command line. Thin: parse flags, call the library, map errors
// to exit codes.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "src/cmd/commands.h"

int main(int argc, char** argv) {
    using namespace qjulia::cmd;
    CLI::App app{"qjulia: a renderer for quaternion Julia and Mandelbrot fractals"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(QJULIA_VERSION));
    CLI::App* info =
        app.add_subcommand("info", "Show the version, SIMD targets, kernels and libraries");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? kOk : kBadInput;
    }

    try {
        if (info->parsed()) return runInfo();
    } catch (const std::exception& e) {
        fmt::print(stderr, "qjulia: error: {}\n", e.what());
        return kFailure;
    }
    return kBadInput;
}
