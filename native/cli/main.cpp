// symcorr: command-line front end of the symcorr library.
#include <cstring>
#include <iostream>

#include "cli_common.h"

namespace {

const char* kUsageText =
    "usage: symcorr <command> [options]\n"
    "\n"
    "commands:\n"
    "  skeleton MESH [-o skel.json] [--obj skel.obj]   extract a curve skeleton\n"
    "  match SOURCE TARGET [-o result.json]            feature-node correspondence (thesis / electors)\n"
    "  prepare MESH... --cache DIR                     prepare shapes once, for later matches\n"
    "  batch --cache DIR --out DIR (--pairs FILE | --one-vs-all S T... | --all-pairs M...)\n"
    "                                                  many pairs, resumable, summary table\n"
    "  info MESH                                       validate a mesh and print its topology\n"
    "  demo [--out DIR]                                skeletons of two generated shapes\n"
    "\n"
    "Run 'symcorr <command> --help' for the options of a command.\n"
    "Exit codes: 0 ok, 1 usage error, 2 bad input, 3 processing failure, 4 internal error.\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace symcorr::cli;
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::cout << kUsageText;
    return argc < 2 ? ExitCode::kUsage : ExitCode::kOk;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::cout << "symcorr 0.1.0\n";
    return kOk;
  }
  const std::string cmd = argv[1];
  if (cmd == "skeleton") return cmd_skeleton(argc, argv);
  if (cmd == "info") return cmd_info(argc, argv);
  if (cmd == "match") return cmd_match(argc, argv);
  if (cmd == "demo") return cmd_demo(argc, argv);
  if (cmd == "prepare") return cmd_prepare(argc, argv);
  if (cmd == "batch") return cmd_batch(argc, argv);
  std::cerr << "symcorr: unknown command '" << cmd << "'\n" << kUsageText;
  return ExitCode::kUsage;
}
