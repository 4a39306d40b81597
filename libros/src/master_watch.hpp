#pragma once
// Survives a restarted ROS master (doc/ros.md, "A restarted master"). Connections between
// nodes are peer to peer and outlive the master, but a restarted master knows nothing:
// roscpp does not register a node's topics again, so a node started afterwards (or
// `rostopic`) would find none of them. MasterWatch polls the master; when it answers again
// after being unreachable, it registers the node's topics with the same master calls
// roscpp made at start (registerPublisher, registerSubscriber), without touching the
// connections that carry the data.
#include <ros/ros.h>

#include <string>
#include <vector>

namespace tactile::ros_nodes {

// A topic of this node as the master lists it: resolved name, message type, direction.
struct Registration {
  std::string topic;
  std::string type;
  bool publisher = false;
};

template <class Message>
Registration publishing(const ros::Publisher& p) {
  return {p.getTopic(), ros::message_traits::datatype<Message>(), true};
}
template <class Message>
Registration subscribing(const ros::Subscriber& s) {
  return {s.getTopic(), ros::message_traits::datatype<Message>(), false};
}

class MasterWatch {
 public:
  // Polls every period_s (wall) from the node's spinner; /rosout is registered too.
  MasterWatch(ros::NodeHandle& nh, std::vector<Registration> topics, double period_s = 0.5);
  int restarts() const { return restarts_; }  // times the master came back

 private:
  void check();
  std::size_t register_again() const;  // how many registrations the master accepted

  std::vector<Registration> topics_;
  ros::WallTimer timer_;
  bool reachable_ = true;
  int restarts_ = 0;
};

}  // namespace tactile::ros_nodes
