# Algorithms: feature maps, critics, the policy interface and its kinds (the Gibbs actor first), the
# algorithm interface and the actor-critic methods. They know the environment interface and Eigen,
# nothing else.
add_library(cipg_algorithms STATIC features.cc critic.cc policy.cc policy_kind.cc gibbs_kind.cc algorithm.cc
                                   actor_critic.cc evaluation.cc batch_kernels.cc)
cipg_library(cipg_algorithms algorithms HEADERS features.h critic.h policy.h policy_kind.h gibbs_kind.h algorithm.h
                                                actor_critic.h evaluation.h)
target_link_libraries(cipg_algorithms PUBLIC cipg_envs Eigen3::Eigen PRIVATE hwy::hwy)
