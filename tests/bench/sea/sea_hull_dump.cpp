// Writes the data behind docs/sea_hull.md's pictures (CSV) into a folder; scripts/plot_sea_hull.py
// runs it and plots. Usage: sea_hull_dump OUT_DIR REPO_ROOT
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "wavecue/physics/hull.hpp"
#include "wavecue/physics/sea.hpp"

using namespace wavecue;
using namespace wavecue::physics;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: sea_hull_dump OUT_DIR REPO_ROOT\n");
    return 2;
  }
  const std::string out = argv[1], root = argv[2];
  const std::vector<HullRegion> regions = {{"tubes", 150, true}, {"rigid", 500, false}};
  for (std::size_t target : {549u, 4000u}) {
    const HullCubes c = build_rib(RibParams{}, {0, target}, regions, {}, {-0.45, 0, 0.35});
    std::ofstream f(out + "/hull_" + std::to_string(target) + ".csv");
    f << "x,y,z,region,exposed,h\n";
    for (std::size_t i = 0; i < c.size(); ++i)
      f << c.x_B()[i] << ',' << c.y_B()[i] << ',' << c.z_B()[i] << ',' << int(c.region()[i]) << ','
        << int(c.exposed_faces()[i]) << ',' << c.edge_m() << '\n';
  }
  {
    std::ofstream f(out + "/hull_convergence.csv");
    f << "target,cubes,h,mass_kg,cm_x,cm_z,tube_mass_kg,exposed_faces\n";
    for (std::size_t target : {100u, 200u, 549u, 1000u, 2000u, 4000u, 10000u, 20000u, 50000u, 100000u}) {
      const HullCubes c = build_rib(RibParams{}, {0, target}, regions, {}, {-0.45, 0, 0.35});
      double tube = 0.0;
      for (std::size_t i = 0; i < c.size(); ++i)
        if (c.region()[i] == 0) tube += c.mass_kg()[i];
      f << target << ',' << c.size() << ',' << c.edge_m() << ',' << c.total_mass_kg() << ','
        << c.p_BCm().x() << ',' << c.p_BCm().z() << ',' << tube << ',' << c.exposed_face_count() << '\n';
    }
  }
  const HullCubes full = load_hull_file(root + "/config/boat/hull_brio620.yaml");
  {
    std::ofstream f(out + "/hull_brio620_totals.txt");
    f << "cubes " << full.size() << " h " << full.edge_m() << " total_mass " << full.total_mass_kg()
      << " cubes_mass " << full.cubes_mass_kg() << " cm " << full.p_BCm().transpose()
      << "\nI_Bcm_B\n" << full.I_Bcm_B() << "\n";
  }
  for (const char* name : {"state3", "state4", "state6"}) {
    auto sea = load_sea_file(root + "/config/sea/" + name + ".yaml");
    {
      std::ofstream f(out + "/sea_" + std::string(name) + "_components.csv");
      f << "amplitude_m,kx,ky,omega,phase,steepness\n";
      for (const auto& c : sea->components())
        f << c.amplitude_m << ',' << c.kx_rad_m << ',' << c.ky_rad_m << ',' << c.omega_rad_s << ','
          << c.phase_rad << ',' << c.steepness << '\n';
    }
    std::ofstream f(out + "/sea_" + std::string(name) + "_grid.csv");
    f << "x,y,eta\n";
    const time_ns t = 10 * kNsPerS;
    for (int iy = 0; iy <= 120; ++iy)
      for (int ix = 0; ix <= 120; ++ix) {
        const double x = -60.0 + ix, y = -60.0 + iy;
        f << x << ',' << y << ',' << sea->height(x, y, t) << '\n';
      }
  }
  {
    // A long-crested steep profile: sine sum (Q = 0) against Gerstner (Q = 1) along x.
    std::ofstream f(out + "/sea_profile.csv");
    f << "x,eta_q0,eta_q1\n";
    SeaState st;
    st.hs_m = 2.0;
    st.tp_s = 7.0;
    st.components = 16;
    st.spreading_s = 0.0;
    st.steepness_q = 0.0;
    const GerstnerSea a = GerstnerSea::from_state(st, 4);
    st.steepness_q = 1.0;
    const GerstnerSea b = GerstnerSea::from_state(st, 4);
    for (double x = 0.0; x <= 150.0; x += 0.25)
      f << x << ',' << a.height(x, 0, 0) << ',' << b.height(x, 0, 0) << '\n';
  }
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
