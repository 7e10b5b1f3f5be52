// Uses each installed library once: the fit library's exponents, the
// simulator's state point, the table's CSV round trip. Exit 0 only if each
// result is what it must be.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "exponents.h"
#include "run.h"
#include "table.h"

int main(int argc, char** argv) {
  if (argc != 2) return 64;
  // Eq. (exponents) at Delta = 1: y_phi = Delta = 1, y_gamma = 2 Delta / (Delta + 4) = 0.4.
  const jamscale::ExponentPair mf = jamscale::mean_field(jamscale::Observable::S, 1.0);
  if (std::abs(mf.a - 1.0) > 1e-12 || std::abs(mf.b - 0.4) > 1e-12) {
    std::printf("consumer: mean-field S exponents %g %g, expected 1 0.4\n", mf.a, mf.b);
    return 1;
  }
  jamscale::RunParams p;
  p.n = 64;
  p.phi = 0.80;
  p.gdot = 1e-2;
  p.strain = 0.3;
  p.discard_strain = 0.1;
  const jamscale::RunResult r = jamscale::run_state_point(p);
  if (!(r.S.value > 0 && r.T.value > 0 && r.S.err > 0)) {
    std::printf("consumer: S = %g +- %g, T = %g: expected positive\n", r.S.value, r.S.err, r.T.value);
    return 2;
  }
  jamscale::Table t;
  t.add_column("phi", {p.phi});
  t.add_column("gdot", {p.gdot});
  t.add_column("S", {r.S.value});
  t.add_column("S_err", {r.S.err});
  jamscale::write_table_csv(argv[1], t);
  const jamscale::Table back = jamscale::read_table(argv[1]);
  if (back.column("S")[0] != r.S.value) {
    std::printf("consumer: the table's S reads back as %.17g, written %.17g\n", back.column("S")[0], r.S.value);
    return 3;
  }
  if (!std::filesystem::exists(std::string(JAMSCALE_SCENES_DIR) + "/demo.toml")) {
    std::printf("consumer: no demo.toml in jamscale_SCENES_DIR = %s\n", JAMSCALE_SCENES_DIR);
    return 4;
  }
  std::printf("consumer: S = %g +- %g at phi = %g, gdot = %g (N = %d); mean-field y_gamma = %g\n", r.S.value,
              r.S.err, p.phi, p.gdot, p.n, mf.b);
  return 0;
}
