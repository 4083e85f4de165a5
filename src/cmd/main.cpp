// src/cmd/main.cpp: the qjulia command line. Thin: parse flags, call the library, map errors
// to exit codes.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <exception>
#include <string>

#include "src/cmd/commands.h"
#include "src/cmd/console.h"
#include "src/scene/scene_loader.h"

int main(int argc, char** argv) {
    using namespace qjulia;
    using namespace qjulia::cmd;
    // A closed stdout or stderr must not kill a render half-way (console.h).
    std::signal(SIGPIPE, SIG_IGN);
    CLI::App app{"qjulia: a renderer for quaternion Julia and Mandelbrot fractals"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(QJULIA_VERSION));
    app.footer(
        "Example:\n"
        "  qjulia render scenes/default.toml -o out/default.exr --preview out/default.png\n\n"
        "Each subcommand has --help. Manual: man qjulia; scene keys: docs/scene-format.md.");
    CLI::App* info =
        app.add_subcommand("info", "Show the version, SIMD targets, kernels and libraries");
    info->footer("Example:\n  qjulia info\n\nManual: man qjulia.");

    RenderArgs render;
    CLI::App* renderCommand = app.add_subcommand("render", "Render a scene file to an image");
    CLI::Option* sceneOption =
        renderCommand->add_option("scene", render.scenePath, "Scene file (TOML)");
    renderCommand
        ->add_option("--from", render.fromImage,
                     "Render the scene an EXR or PNG of qjulia embeds, as it was rendered")
        ->excludes(sceneOption);
    renderCommand->add_option("-o,--output", render.output,
                              "Output image (.exr, .png, .jpg, .tif)");
    renderCommand->add_option("--preview", render.preview,
                              "Also write an 8-bit preview (.png, .jpg)");
    renderCommand->add_option("--width", render.width, "Image width")->check(CLI::Range(1, 65535));
    renderCommand->add_option("--height", render.height, "Image height")
        ->check(CLI::Range(1, 65535));
    renderCommand->add_option("--spp", render.samples, "Samples per pixel")
        ->check(CLI::Range(1, 4096));
    renderCommand->add_option("--threads", render.threads, "Worker threads (default: all)")
        ->check(CLI::Range(1, 4096));
    renderCommand->add_option("--kernel", render.kernel,
                              "scalar, auto, or a SIMD target (qjulia info)");
    renderCommand->add_option("--set", render.sets,
                              "Override a scene key: key.path=value (TOML value)");
    renderCommand->add_option("--crop", render.crop, "Render only X0 Y0 X1 Y1 (EXR data window)")
        ->expected(4);
    renderCommand->add_option("--memory-limit", render.memoryLimit,
                              "Refuse renders whose buffers exceed this (default: 75% of RAM)");
    renderCommand->add_flag("-q,--quiet", render.quiet, "No progress output");
    renderCommand->footer(
        "Example:\n"
        "  qjulia render scenes/default.toml -o out/c.exr --width 1920 --height 1080 \\\n"
        "      --set 'fractal.c=[-0.4,0.6,0,0]' --preview out/c.png\n"
        "  qjulia render --from out/c.exr -o out/again.exr\n\n"
        "Exit codes: 0 ok, 1 render or I/O failure, 2 bad input, 130/143 interrupted.\n"
        "Manual: man qjulia; scene keys: docs/scene-format.md.");

    AnimateArgs animate;
    CLI::App* animateCommand = app.add_subcommand(
        "animate", "Render an animation or a parameter sweep: resumable, sharded for job arrays");
    animateCommand->add_option("scene", animate.scenePath, "Scene file with [animation] or [sweep]")
        ->required();
    animateCommand->add_option("-o,--output", animate.output,
                               "Output pattern, #### = frame (default: [output] path + _####)");
    CLI::Option* framesOption =
        animateCommand->add_option("--frames", animate.frames, "Frames or variants A-B[:STEP]");
    animateCommand->add_option("--shard", animate.shard,
                               "Render frames f with f mod N = I (default: from Slurm/k8s env)");
    animateCommand->add_flag("--resume", animate.resume,
                             "Skip frames whose file is complete and from this scene");
    animateCommand->add_flag("--status", animate.status,
                             "Report done, missing and stale frames; render nothing");
    animateCommand->add_option("--contact-sheet", animate.contactSheet,
                               "Assemble the frames into one labelled image (.png, .jpg)");
    animateCommand->add_option("--width", animate.width, "Image width")
        ->check(CLI::Range(1, 65535));
    animateCommand->add_option("--height", animate.height, "Image height")
        ->check(CLI::Range(1, 65535));
    animateCommand->add_option("--spp", animate.samples, "Samples per pixel")
        ->check(CLI::Range(1, 4096));
    animateCommand->add_option("--threads", animate.threads, "Worker threads (default: all)")
        ->check(CLI::Range(1, 4096));
    animateCommand->add_option("--kernel", animate.kernel,
                               "scalar, auto, or a SIMD target (qjulia info)");
    animateCommand->add_option("--set", animate.sets,
                               "Override a scene key: key.path=value (TOML value)");
    animateCommand->add_option("--memory-limit", animate.memoryLimit,
                               "Refuse frames whose buffers exceed this (default: 75% of RAM)");
    animateCommand->add_flag("--discard", animate.discard,
                             "Render but write nothing (measures pure render time)");
    animateCommand->add_flag("-q,--quiet", animate.quiet, "No progress output");
    animateCommand->footer(
        "Examples:\n"
        "  qjulia animate scenes/animation/rotation-4d.toml\n"
        "  qjulia animate scenes/animation/sweep-c.toml --contact-sheet out/sweep-c/sheet.png\n"
        "  sbatch --array=0-7 scripts/slurm/render-array.sbatch SCENE.toml 'out/f_####.exr'\n\n"
        "Manual: man qjulia; farms: docs/farm.md; sequence keys: docs/scene-format.md.");

    ExploreArgs explore;
    CLI::App* exploreCommand = app.add_subcommand(
        "explore", "Explore a scene live in the browser: a local server and its page");
    exploreCommand->add_option("scene", explore.scenePath,
                               "Scene file to start from (default: the built-in default scene)");
    exploreCommand->add_option("--port", explore.port, "Port to listen on; 0 picks a free one")
        ->check(CLI::Range(0, 65535));
    exploreCommand->add_option("--bind", explore.bind,
                               "Address to listen on (default 127.0.0.1: this machine only)");
    exploreCommand->add_option("--save-dir", explore.saveDir,
                               "Folder that saved scenes and stills go into (default: .)");
    exploreCommand->add_option("--allow-host", explore.allowHosts,
                               "Another name the browser may reach the server by (Host header)");
    exploreCommand->add_option("--threads", explore.threads, "Worker threads (default: all)")
        ->check(CLI::Range(1, 4096));
    exploreCommand->footer(
        "Example:\n"
        "  qjulia explore scenes/default.toml --save-dir out\n"
        "  then open the URL it prints; from another machine: ssh -L 8765:127.0.0.1:8765 HOST\n\n"
        "The URL carries a token that every request needs. Ctrl-C stops the server.\n"
        "Manual: man qjulia; the page and its API: docs/explore.md.");

    // A first word that is no option and no subcommand is a misspelt command: name it, rather
    // than CLI11's "A subcommand is required".
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    if (argc > 1 && argv[1][0] != '-' &&
        std::find(names.begin(), names.end(), argv[1]) == names.end()) {
        const std::string guess = scene::closestMatch(argv[1], names);
        say(stderr, "qjulia: error: unknown command '{}'{} (qjulia --help lists the commands)\n",
            argv[1], guess.empty() ? "" : fmt::format("; did you mean '{}'?", guess));
        return kBadInput;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? kOk : kBadInput;
    }

    animate.framesGiven = framesOption->count() > 0;
    try {
        if (info->parsed()) return runInfo();
        if (renderCommand->parsed()) return runRender(render);
        if (animateCommand->parsed()) return runAnimate(animate);
        if (exploreCommand->parsed()) return runExplore(explore);
    } catch (const std::exception& e) {
        say(stderr, "qjulia: error: {}\n", e.what());
        return exitCodeFor(e);
    }
    return kBadInput;
}
