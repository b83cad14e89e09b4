// fourpop render: a PNG cut through a snapshot (filling factor colour map), as in the paper's
// figures. Local, no server.
#include "fourpop/io/render.hpp"

#include <memory>

#include "commands/commands.hpp"
#include "fourpop/io/snapshot.hpp"
#include "numbers.hpp"
#include "output.hpp"

namespace fourpop::client {
namespace {

// "0.1:0.6" -> {0.1, 0.6}; throws CommandError(usage) otherwise.
std::pair<double, double> parse_phi_range(const std::string& text) {
  const auto usage = [&] {
    return CommandError(ExitCode::usage,
                        "--phi-range '" + text + "' is not LOW:HIGH with 0 <= LOW < HIGH <= 1");
  };
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw usage();
  double low = 0, high = 0;
  try {
    std::size_t used_low = 0, used_high = 0;
    low = std::stod(text.substr(0, colon), &used_low);
    high = std::stod(text.substr(colon + 1), &used_high);
    if (used_low != colon || used_high != text.size() - colon - 1) throw usage();
  } catch (const std::logic_error&) {
    throw usage();
  }
  if (!(low >= 0 && low < high && high <= 1)) throw usage();
  return {low, high};
}

}  // namespace

Command add_render_command(CLI::App& parent, Context& context) {
  struct Options {
    std::string snapshot;
    std::string output;
    RenderOptions render;
    std::string phi_range = "0.1:0.6";
    std::optional<std::string> title;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = parent.add_subcommand(
      "render",
      "Draw a snapshot as a PNG: a slab cut through the centre of mass in the x-y "
      "plane, particles coloured by filling factor");
  command
      ->add_option("snapshot", options->snapshot, "snapshot file (.h5) written by run --snapshots")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--output,-o", options->output, "PNG file to write")->required();
  command->add_option("--width", options->render.width_px, "picture width, px")
      ->default_val(1000)
      ->transform(decimal_integer())
      ->check(CLI::Range(200, 10000));
  command->add_option("--height", options->render.height_px, "picture height, px")
      ->default_val(700)
      ->transform(decimal_integer())
      ->check(CLI::Range(150, 10000));
  command->add_option("--phi-range", options->phi_range, "colour bar range of φ, LOW:HIGH")
      ->default_val("0.1:0.6");
  command
      ->add_option("--slab-half-thickness", options->render.slab_half_thickness_m,
                   "half-thickness of the cut, m (default: the median smoothing length)")
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--view-half-width", options->render.view_half_width_m,
                   "half-width of the field of view, m (default: fit the cut; fix it for a "
                   "sequence of frames)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--title", options->title, "title (default: the snapshot's time)");

  return {
      command, [options, &context]() -> int {
        const auto [low, high] = parse_phi_range(options->phi_range);
        RenderOptions render = options->render;
        render.filling_factor_low = low;
        render.filling_factor_high = high;
        const Snapshot snapshot = read_snapshot(options->snapshot);
        render.title = options->title ? *options->title : "t = " + readable(snapshot.time_s) + " s";
        render_cut_png(snapshot.particles, snapshot.matrix_density_kgpm3, render, options->output);
        context.streams.err << "fourpop: wrote " << options->output << " ("
                            << snapshot.particles.size()
                            << " particles, t = " << readable(snapshot.time_s) << " s)\n";
        return 0;
      }};
}

}  // namespace fourpop::client
