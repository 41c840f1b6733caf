// The sweep report: a tiny real sweep renders every figure it has points
// for, says which it cannot draw, references only files that exist, and
// loads in headless Chromium (Debian chromium) with every image decoded.
#include <filesystem>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "helpers.hpp"

using namespace greenpack;

TEST(Report, TinySweepRendersEveryFigureAndLoadsInChromium) {
  const std::string d = test::temp_dir("report") + "/sweep";
  std::filesystem::remove_all(d);
  const test::Cli r = test::run_cli("sweep --quiet -o " + d +
                                    " --jobs 2 --set packing.cells=6 --set perturbation.cluster_radius=1.2"
                                    " --set sweep.friction=0,0.1,1 --set sweep.force=0.01,0.05");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("report: "), std::string::npos) << r.out;
  const std::string html = test::slurp(d + "/report/index.html");
  // every figure 2..14 is there, drawn or explained
  for (int k = 2; k <= 14; ++k) EXPECT_NE(html.find("<h2>Figure " + std::to_string(k) + ":"), std::string::npos) << k;
  EXPECT_NE(html.find("Not drawn: no F_app series with three or more points"), std::string::npos);  // Fig. 12 on 2 mu > 0
  EXPECT_EQ(html.find("{/Symbol"), std::string::npos) << "gnuplot markup in the page's text";
  // every referenced file exists and is not empty
  const std::regex ref(R"((?:src|href)=\"([^\"]+)\")");
  std::set<std::string> refs;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref); it != std::sregex_iterator(); ++it) refs.insert((*it)[1]);
  int images = 0;
  for (const auto& f : refs) {
    const std::string path = d + "/report/" + f;
    ASSERT_TRUE(std::filesystem::exists(path)) << f;
    EXPECT_GT(std::filesystem::file_size(path), 0u) << f;
    images += f.size() > 4 && f.substr(f.size() - 4) == ".png";
  }
  EXPECT_GE(images, 13);
  // gnuplot scripts re-render from the kept data
  EXPECT_EQ(std::system(("cd " + d + "/report && gnuplot fig04_profiles_mu.gp").c_str()), 0);

  // headless Chromium: the page loads and every image decodes
  const std::string cmd = "timeout 120 chromium --headless=new --no-sandbox --disable-gpu --virtual-time-budget=5000 "
                          "--enable-logging=stderr --v=0 --dump-dom file://" + d + "/report/index.html 2>" + d + "/chromium.log";
  const test::Cli browser = test::run_shell(cmd);
  const std::string& dom = browser.out;
  ASSERT_EQ(browser.rc, 0) << "headless chromium failed (Debian package chromium; `make deps`)";
  EXPECT_NE(dom.find("data-images=\"" + std::to_string(images) + "\""), std::string::npos) << dom.substr(0, 400);
  EXPECT_NE(dom.find("data-broken-images=\"0\""), std::string::npos);
  const std::string log = test::slurp(d + "/chromium.log");
  EXPECT_EQ(log.find("Uncaught"), std::string::npos) << log;
  EXPECT_EQ(log.find("Failed to load resource"), std::string::npos) << log;
}
