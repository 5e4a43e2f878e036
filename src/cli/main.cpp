// attitude: see, teach and test 3D orientation interpolation. Subcommands are
// in cli/*_command.cpp; this file only dispatches and maps errors to exit
// statuses (SPEC section 6: 0 ok, 1 run-time failure, 2 bad input or usage).
#include <exception>
#include <iostream>

#include "cli/commands.hpp"
#include "media/animation.hpp"

int main(int argc, char** argv) {
    using namespace attitude::cli;
    CLI::App app{
        "attitude: see, teach and test 3D orientation interpolation.\n"
        "Keys are orientation specs such as fixed:xyz:0,90,0 or axis:0,1,0:90 (docs/cli.md).",
        "attitude"};
    app.set_version_flag("--version", std::string("attitude ") + ATTITUDE_VERSION);
    // Where the data is read from (an installed copy's own share/attitude,
    // $ATTITUDE_DATA_DIR, or the checkout's assets/): for bug reports and
    // packagers.
    app.add_flag_callback(
        "--data-folder",
        [] {
            std::cout << data_folder() << "\n";
            throw CLI::Success();
        },
        "print the folder the bundled aircraft and presets are read from, and exit");
    // Which video writer module a clip would load (media/animation.hpp).
    int media_status = kExitOk;
    app.add_flag_callback(
        "--media-module",
        [&media_status] {
            const auto found = attitude::media::media_module_path();
            if (found) {
                std::cout << *found << "\n";
            } else {
                std::string tried;
                for (const auto& c : attitude::media::media_module_candidates())
                    tried += (tried.empty() ? "" : ", ") + c;
                print_error(std::cerr, "no video writer module (attitude-media.so) at " + tried);
                media_status = kExitFailure;
            }
            throw CLI::Success();
        },
        "print the video writer module (attitude-media.so) that .mp4, .webm, .gif and .apng output "
        "load, and exit");
    app.require_subcommand(1);
    app.failure_message([](const CLI::App* a, const CLI::Error& e) {
        std::string m = e.what();
        m += "\nRun '" + a->get_name() + " --help' for usage.";
        return m;
    });

    InterpArgs interp;
    PipelineArgs pipeline;
    InfoArgs info;
    ShotArgs shot;
    ViewArgs view;
    GoldenArgs golden;
    ExportArgs export_args;
    CLI::App* interp_cmd = add_interp_command(app, interp);
    CLI::App* pipeline_cmd = add_pipeline_command(app, pipeline);
    CLI::App* info_cmd = add_info_command(app, info);
    CLI::App* shot_cmd = add_shot_command(app, shot);
    CLI::App* view_cmd = add_view_command(app, view);
    CLI::App* golden_cmd = add_golden_command(app, golden);
    CLI::App* export_cmd = add_export_command(app, export_args);

    // CLI11 reports a misspelt subcommand or a stray option before the
    // subcommand as "A subcommand is required"; name the culprit instead.
    if (argc > 1) {
        const std::string first = argv[1];
        const bool known = first == "interp" || first == "pipeline" || first == "info" ||
                           first == "shot" || first == "view" || first == "golden" ||
                           first == "export" || first == "--help" || first == "-h" ||
                           first == "--version" || first == "--data-folder" ||
                           first == "--media-module";
        if ((first == "--data-folder" || first == "--media-module") && argc > 2) {
            print_error(std::cerr, first + " takes nothing after it (got '" + argv[2] + "')");
            return kExitBadInput;
        }
        if (!known) {
            print_error(std::cerr,
                        (first.starts_with("-") ? "unknown option '" : "unknown subcommand '") +
                            first +
                            "' (subcommands: interp, pipeline, info, shot, view, golden, export)");
            std::cerr << "Run 'attitude --help' for usage.\n";
            return kExitBadInput;
        }
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::Success&) {  // --data-folder or --media-module printed it
        return media_status;
    } catch (const CLI::ParseError& e) {
        print_error(std::cerr, e.what());
        std::cerr << "Run 'attitude --help' or 'attitude SUBCOMMAND --help' for usage.\n";
        return kExitBadInput;
    }

    try {
        if (interp_cmd->parsed()) return run_interp(interp, std::cout, std::cerr);
        if (pipeline_cmd->parsed()) return run_pipeline(pipeline, std::cout, std::cerr);
        if (info_cmd->parsed()) return run_info(info, std::cout, std::cerr);
        if (shot_cmd->parsed()) return run_shot(shot, std::cout, std::cerr);
        if (golden_cmd->parsed()) return run_golden(golden, std::cout, std::cerr);
        if (export_cmd->parsed()) return run_export(export_args, std::cout, std::cerr);
        if (view_cmd->parsed()) return run_view(view, std::cout, std::cerr);
    } catch (const std::exception& e) {
        // Nothing should get here; if something does, say so rather than abort.
        print_error(std::cerr, std::string("internal error: ") + e.what());
        return kExitFailure;
    }
    return kExitBadInput;
}
