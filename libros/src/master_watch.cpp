#include "master_watch.hpp"

#include <ros/master.h>
#include <ros/xmlrpc_manager.h>

#include <utility>

namespace tactile::ros_nodes {

MasterWatch::MasterWatch(ros::NodeHandle& nh, std::vector<Registration> topics, double period_s)
    : topics_(std::move(topics)) {
  topics_.push_back({"/rosout", "rosgraph_msgs/Log", true});  // every roscpp node's log
  timer_ = nh.createWallTimer(ros::WallDuration(period_s),
                              [this](const ros::WallTimerEvent&) { check(); });
}

void MasterWatch::check() {
  const bool up = ros::master::check();
  if (up == reachable_) return;
  reachable_ = up;
  if (!up) {
    ROS_WARN("%s: the ROS master is unreachable; the connections to other nodes stay",
             ros::this_node::getName().c_str());
    return;
  }
  ++restarts_;
  const std::size_t accepted = register_again();
  ROS_WARN("%s: the ROS master is back: registered %zu of %zu topics again",
           ros::this_node::getName().c_str(), accepted, topics_.size());
}

// Subscribers learn of publishers that register later through the master's
// publisherUpdate calls, which roscpp answers as usual; the list a registerSubscriber call
// returns is not applied, since a publisher not registered again yet would be missing from
// it and roscpp would drop its working connection.
std::size_t MasterWatch::register_again() const {
  std::size_t accepted = 0;
  for (const Registration& r : topics_) {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    args[1] = r.topic;
    args[2] = r.type;
    args[3] = ros::XMLRPCManager::instance()->getServerURI();
    if (ros::master::execute(r.publisher ? "registerPublisher" : "registerSubscriber", args, result,
                             payload, false)) {
      ++accepted;
    }
  }
  return accepted;
}

}  // namespace tactile::ros_nodes
