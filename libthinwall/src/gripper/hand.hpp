// The hand view of a gripper (issue 12): the serial chains from the palm are fingers, each closed
// by one drive that moves its closing joints together (couplings such as the Barrett hand's medial
// and distal joints), and one spread drive that turns the spread joints of several fingers.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "gripper/model.hpp"
#include "gripper/parallel_jaw.hpp"

namespace tw::gripper {

// A joint moved by a drive: value = open value + rate * drive, clamped into the joint's limits.
struct DrivenJoint {
  int joint = -1;
  double rate = 1;
};

// One finger: the chain of links from the palm to its tip and the joints its drive closes.
struct Finger {
  std::string name;                // the first link of the chain
  std::vector<int> links;          // every link of the chain (palm excluded), root to tip
  std::vector<int> joints;         // every movable joint of the chain, root to tip
  std::vector<DrivenJoint> closing;
  int spread = -1;                 // the chain's spread joint, or -1
  double drive_max = 0;            // the drive value where every closing joint is at its limit
};

// A hand: fingers, the spread drive, the palm and approach axis; immutable once built.
struct Hand {
  ModelPtr model;
  std::vector<Finger> fingers;
  std::vector<DrivenJoint> spread;      // joints turned by the spread drive
  double spread_max = 0;                // the spread drive's range is [0, spread_max]
  std::vector<int> palm_links;          // links with geometry that no finger moves
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();  // root frame, palm -> fingertips
  Eigen::Vector3d palm_centre = Eigen::Vector3d::Zero();  // root frame, front of the palm on its axis
  std::vector<double> open_values;      // every joint's value with the hand open (mimics resolved)
  std::string config_path;              // override file used, or ""
  std::string derivation;               // "derived" or "override <file>" for the drives

  // Every joint's value (mimics included) at a spread drive value and one closing drive per finger.
  std::vector<double> joint_values(double spread_drive, const std::vector<double>& closing_drives) const;
};

using HandPtr = std::shared_ptr<const Hand>;

// Loads a URDF as a hand (options as for parallel jaws: loading, override file): fingers from the tree, closing directions and spread joints derived, or
// read from the override file ("closing_joints", "spread_joints", "approach"; docs/grippers.md).
// TW_ERR_PARSE names the file and what could not be derived.
HandPtr load_hand(const std::string& urdf_path, const GripperOptions& options);

}  // namespace tw::gripper
