// The subcommands of the pileplan program. Each one lives in its own cmd_*.cpp file, registers
// its options on the CLI11 app and hands back the function that runs it.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace pileplan::cli {

using CommandRun = std::function<int()>;

class CommandTable {
 public:
  void add(CLI::App* sub, CommandRun run) { entries_.emplace_back(sub, std::move(run)); }
  const std::vector<std::pair<CLI::App*, CommandRun>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<CLI::App*, CommandRun>> entries_;
};

void register_support(CLI::App& app, CommandTable& table);
void register_eval(CLI::App& app, CommandTable& table);
void register_ik(CLI::App& app, CommandTable& table);
void register_monitor(CLI::App& app, CommandTable& table);
void register_correct(CLI::App& app, CommandTable& table);
void register_validate(CLI::App& app, CommandTable& table);
void register_render(CLI::App& app, CommandTable& table);
void register_sim(CLI::App& app, CommandTable& table);  // cmd_sim.cpp: the group `sim`
// A cloud's points and colours (empty: none), as pileplan-perceive reads them; pileplan itself
// has no reader (it does not link PCL) and hands `draw --cloud` to pileplan-perceive.
using CloudLoader =
    std::function<std::pair<std::vector<Eigen::Vector3f>, std::vector<std::array<std::uint8_t, 3>>>(
        const std::string& path)>;
void register_draw(CLI::App& app, CommandTable& table, const CloudLoader& load_cloud = {});
void register_perceive(CLI::App& app, CommandTable& table);
// cmd_view.cpp; `view --cloud` runs in pileplan-perceive too.
void register_view(CLI::App& app, CommandTable& table, const CloudLoader& load_cloud = {});

}  // namespace pileplan::cli
