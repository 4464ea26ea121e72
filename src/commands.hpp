#pragma once
/// The subcommands of the primgrasp program, one file each; main.cpp registers them all.
#include <CLI/CLI.hpp>

namespace primgrasp::cli {

void add_info_command(CLI::App& app);     // command_info.cpp: objects of a scene or mesh
void add_hand_command(CLI::App& app);     // command_hand.cpp: a hand model
void add_render_command(CLI::App& app);   // command_render.cpp: the virtual depth camera
void add_extract_command(CLI::App& app);  // command_extract.cpp: perception
void add_plan_commands(CLI::App& app);    // command_plan.cpp: plan and compare
void add_trial_command(CLI::App& app);    // command_trial.cpp: the thesis's robot experiment
void add_batch_commands(CLI::App& app);   // command_batch.cpp: batch, batch-merge, batch-export
void add_view_command(CLI::App& app);     // command_view.cpp: the viewer of a saved result

}  // namespace primgrasp::cli
