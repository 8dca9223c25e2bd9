// A small run directory as the recorder writes it (docs/metrics.md), made by the tests: 8 agents
// of smoke20's cube over 3 rows, with an agent-agent collision at 0.2 s.
#pragma once

#include "flip/scenario/loader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace flip::report::testing {

inline void writeFile(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

inline void writeRunDir(const std::filesystem::path& dir, bool with_scenario = true) {
  if (with_scenario) {
    const auto count = scenario::parseOverride("agents.count=8");
    const auto s =
        scenario::loadScenario(std::string(FLIP_SCENARIO_DIR) + "/smoke20.yaml", {*count});
    ASSERT_TRUE(s) << s.error().message;
    writeFile(dir / "scenario.yaml", scenario::toYaml(*s));
  }
  writeFile(dir / "summary.json",
            R"({"agents": 8, "agents_reached_goal": 8, "normal_agents": 8, "collisions_agent": 1,
                "collisions_obstacle": 0, "e_dist_normal_mean": 0.05, "final": true})");
  std::string metrics =
      "sim_time_s,wall_s,status,agents,normal_agents,abnormal_agents,down_agents,colliding_agents,"
      "e_dist,e_dist_normal,laplacian,min_agent_distance_m,closest_first,closest_second,"
      "min_obstacle_clearance_m,min_clearance_agent,collisions_obstacle,collisions_agent,goal_x,"
      "goal_y,goal_z\n";
  std::string positions = "sim_time_s,agent,x,y,z,vx,vy,vz,flags\n";
  for (int row = 0; row < 3; ++row) {
    const double t = 0.1 * row;
    metrics += std::to_string(t) + ",0,ok,8,8,0,0," + (row == 2 ? "2" : "0") + ",0.01,0.01,0.001," +
               (row == 2 ? "0.25" : "1.8") + ",3,5,0.5,0,0," + (row == 2 ? "1" : "0") +
               ",30,0,2.5\n";
    for (int i = 0; i < 8; ++i) {
      // A cube of 8 with 1.8 m sides, moving along x.
      const int ix = i % 2, iy = (i / 2) % 2, iz = i / 4;
      const double x = ix * 1.8 + t, y = iy * 1.8, z = iz * 1.8 + 1.0;
      positions += std::to_string(t) + "," + std::to_string(i) + "," + std::to_string(x) + "," +
                   std::to_string(y) + "," + std::to_string(z) + ",1,0,0," +
                   (row == 2 && (i == 3 || i == 5) ? "4" : "0") + "\n";
    }
  }
  writeFile(dir / "metrics.csv", metrics);
  writeFile(dir / "positions.csv", positions);
  writeFile(dir / "planning.csv",
            "sim_time_s,agent,seq,stamp_s,start_time_s,pieces,duration_s,status,iterations,"
            "plan_ms,ofps_ms,inliers,neighbours,age_s,latency_ms,after_start\n"
            "nan,0,1,0,0,1,10,100,0,0,0,0,4,nan,2,0\n"
            "0.1,0,2,0.1,0.1,3,10,0,20,4.5,0.2,7,7,0.001,1.2,1\n"
            "0.2,1,2,0.2,0.2,3,10,0,20,6.5,0.2,7,7,0.001,1.2,1\n");
  writeFile(
      dir / "network.csv",
      "sim_time_s,participant,datagrams_received,datagrams_dropped,datagrams_delayed,"
      "delay_mean_ms,samples_accepted,samples_rejected\n0,0,10,1,0,0,4,0\n0.2,1,10,2,3,0,4,1\n");
  writeFile(
      dir / "events.jsonl",
      R"({"type":"event","kind":"agent_up","sim_time":0.0,"agent":0,"other":null})"
      "\n"
      R"({"type":"event","kind":"collision_agent","sim_time":0.2,"end_time":0.2,"agent":3,"other":5,"position":[1.8,1.8,1.0],"counted_start":true})"
      "\n");
  writeFile(dir / "agents.csv", "agent,reached_goal,final_x\n0,1,28.2\n1,1,31.8\n");
}

}  // namespace flip::report::testing
