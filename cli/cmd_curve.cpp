// `lenswave curve smooth|edit|fit`: multiresolution curves (the primer, part 2).
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cli/commands.h"
#include "curves/multires_curve.h"
#include "io/curve_io.h"
#include "io/io_error.h"

namespace lw::cli {
namespace {

// The input as a cubic B-spline at the finest level its samples support
// (two samples per control point, at most level 10), by least squares.
curves::MultiresCurve as_multires(const std::string& path, int finest) {
  const std::vector<curves::Point> samples = read_curve(path);
  if (finest < 0) {
    finest = 0;
    while (finest < 10 && curves::function_count(3, finest + 1) * 2 <= static_cast<int>(samples.size())) ++finest;
  }
  return curves::MultiresCurve(3, finest, curves::least_squares_fit(3, finest, samples));
}

template <class F>
void guarded(const std::string& path, F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    throw IoError(path, e.what());
  }
}

}  // namespace

void add_curve(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "curve",
      "Multiresolution curves: the input (SVG path or polyline, or \"x y\" text) becomes a cubic\n"
      "endpoint-interpolating B-spline at the finest level its points support, kept as a coarse curve plus wavelet\n"
      "details per level. Output: SVG (a cubic Bezier path) or text samples, by extension.");
  cmd->require_subcommand(1);
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto finest = std::make_shared<int>(-1);
  const auto common = [&](CLI::App* sub) {
    sub->add_option("INPUT", *in, "Curve: .svg or .txt")->required();
    sub->add_option("-o,--output", *out, "Result: .svg or .txt")->required();
    sub->add_option("--finest", *finest, "Finest level J (2^J + 3 control points; default: from the input's density)")
        ->check(CLI::Range(0, 14));
  };

  auto* smooth = cmd->add_subcommand("smooth", "Smooth to a continuous level: 2.5 keeps half of level 2's details");
  common(smooth);
  auto level = std::make_shared<double>(2);
  smooth->add_option("--level", *level, "Continuous level in [0, J] (default 2)");
  smooth->callback([=] {
    guarded(*in, [&] {
      const curves::MultiresCurve c = as_multires(*in, *finest);
      write_curve(*out, 3, c.finest(), c.smoothed(*level));
    });
  });

  auto* edit = cmd->add_subcommand(
      "edit", "Edit the sweep (move a control point of level J, keeping the finer detail) or the character\n"
              "(the details from level J up replaced by another curve's, in the curve's own tangent/normal frame)");
  common(edit);
  auto edit_level = std::make_shared<int>(0);
  auto move = std::make_shared<std::string>();
  auto character = std::make_shared<std::string>();
  edit->add_option("--level", *edit_level, "Level J of the edit (default 0: the coarsest)")->check(CLI::NonNegativeNumber);
  edit->add_option("--move", *move, "K:DX,DY: move control point K of level J by (DX, DY)");
  edit->add_option("--character", *character, "Curve whose details (levels >= J) replace the input's");
  edit->callback([=] {
    guarded(*in, [&] {
      if (move->empty() == character->empty()) throw std::invalid_argument("give --move K:DX,DY or --character CURVE");
      curves::MultiresCurve c = as_multires(*in, *finest);
      if (!move->empty()) {
        int k = 0;
        double dx = 0, dy = 0;
        if (std::sscanf(move->c_str(), "%d:%lf,%lf", &k, &dx, &dy) != 3 || !std::isfinite(dx) || !std::isfinite(dy))
          throw std::invalid_argument("--move wants K:DX,DY, e.g. 2:10,-5");
        c.move_control_point(*edit_level, k, {dx, dy});
      } else {
        const curves::MultiresCurve other = as_multires(*character, c.finest());
        c.replace_character(other, *edit_level);
      }
      write_curve(*out, 3, c.finest(), c.control());
    });
  });

  auto* fit = cmd->add_subcommand("fit", "Fit the input within a maximum distance using as few wavelet coefficients as possible");
  common(fit);
  auto tolerance = std::make_shared<double>(1);
  fit->add_option("--tolerance", *tolerance, "Largest distance allowed from an input point to the curve (default 1)")
      ->check(CLI::PositiveNumber);
  fit->callback([=] {
    guarded(*in, [&] {
      const curves::CurveFit f = curves::fit_curve(3, read_curve(*in), *tolerance);
      write_curve(*out, 3, f.curve.finest(), f.curve.control());
      std::printf("{\"coefficients\": %lld, \"of\": %lld, \"max_error\": %.6g, \"finest_level\": %d}\n", f.kept, f.total,
                  f.max_error, f.curve.finest());
    });
  });
}

}  // namespace lw::cli
