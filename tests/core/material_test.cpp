// Table 1 materials load with the elastic speeds DESIGN.md quotes; broken
// material files are rejected naming the file and key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/material.hpp"

namespace {

TEST(Material, Al2024SpeedsMatchDesign) {
  const auto m = hvi::load_material("al2024");
  // DESIGN.md: cL = 6531 m/s, cT = 3205 m/s, plate speed 5585 m/s, nu = 0.342.
  EXPECT_NEAR(m.longitudinal_speed_m_s(), 6531.0, 1.0);
  EXPECT_NEAR(m.shear_speed_m_s(), 3205.0, 1.0);
  EXPECT_NEAR(m.plate_speed_m_s(), 5585.0, 1.0);
  EXPECT_NEAR(m.poisson_ratio(), 0.342, 1e-3);
  EXPECT_DOUBLE_EQ(m.failure_stress_pa, 400e6);
  EXPECT_DOUBLE_EQ(hvi::load_material("al1100").failure_stress_pa, 185e6);
}

TEST(Material, BadFilesAreRejected) {
  const auto dir = std::filesystem::temp_directory_path() / "hvi_material_test";
  std::filesystem::create_directories(dir);
  std::ifstream src(std::string(HVI_DATA_DIR) + "/materials/al2024.toml");
  const std::string good((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
  auto check = [&](const std::string& text, const std::string& expect) {
    const auto p = dir / "m.toml";
    std::ofstream(p) << text;
    try {
      hvi::read_material_file(p);
      ADD_FAILURE() << "accepted: " << expect;
    } catch (const hvi::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  };
  check(good + "colour = 3\n", "unknown key 'colour'");
  check("name = \"x\"\n", "missing key");
  std::string negative = good;
  negative.replace(negative.find("density_kg_m3 = 2785.0"), 22, "density_kg_m3 = -1.0");
  check(negative, "key 'density_kg_m3': expected a positive number");
  std::string text = good;
  text.replace(text.find("shear_modulus_pa = 28.6e9"), 25, "shear_modulus_pa = \"a\"");
  check(text, "expected a finite number");
  std::string soft = good;  // a cap below the initial yield stress is impossible
  soft.replace(soft.find("max_yield_stress_pa = 760.0e6"), 29, "max_yield_stress_pa = 1.0e6");
  check(soft, "max_yield_stress_pa must not be below yield_stress_pa");
  check("density_kg_m3 = = 2\n", "m.toml:1");
  EXPECT_THROW(hvi::load_material("unobtainium"), hvi::InputError);
  EXPECT_THROW(hvi::load_material("../x"), hvi::InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
