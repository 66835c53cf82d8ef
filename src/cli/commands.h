#pragma once
// Each pcannotate sub-command registers itself on the app; its callback stores the exit status
// (0 success, 1 bad input or failed write) in `exitCode`.

namespace CLI {
class App;
}

namespace pcan::cli {

void addInfoCommand(CLI::App& app, int& exitCode);
void addConvertCommand(CLI::App& app, int& exitCode);
// normals and ptx2ply
void addNormalsCommands(CLI::App& app, int& exitCode);
void addSimulateCommand(CLI::App& app, int& exitCode);
// select sphere|box|obb|region
void addSelectCommand(CLI::App& app, int& exitCode);
// annotate (--ops, --recover) and replay
void addAnnotateCommands(CLI::App& app, int& exitCode);
// labels export|stats
void addLabelsCommand(CLI::App& app, int& exitCode);
// segment planes
void addSegmentCommand(CLI::App& app, int& exitCode);
// render
void addRenderCommand(CLI::App& app, int& exitCode);

}  // namespace pcan::cli
