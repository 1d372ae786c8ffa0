# Independent cross-check of `nsq inspect --json` against Orocos KDL (kdl_crosscheck.py).
# PyKDL is a Debian package (python3-pykdl) for the system interpreter only, so these tests run
# /usr/bin/python3 explicitly, never a pyenv/virtualenv python that happens to be on PATH.
execute_process(COMMAND ${NSQ_SYSTEM_PYTHON} -c "import PyKDL"
                RESULT_VARIABLE nsq_pykdl_missing OUTPUT_QUIET ERROR_QUIET)
if(nsq_pykdl_missing)
  message(WARNING "crosscheck: ${NSQ_SYSTEM_PYTHON} cannot import PyKDL (Debian package "
                  "python3-pykdl); the crosscheck.kdl_* tests will fail")
endif()

set(NSQ_KDL_CROSSCHECK ${CMAKE_CURRENT_SOURCE_DIR}/kdl_crosscheck.py)
set(NSQ_PANDA_URDF ${PROJECT_SOURCE_DIR}/assets/panda/panda.urdf)
set(NSQ_ARM7_URDF ${PROJECT_SOURCE_DIR}/tests/data/arm7.urdf)

# Each check runs nsq inspect once per configuration: under the sanitizers (NSQ_SANITIZE) the
# instrumented binary loads the Panda many times slower, so it gets more time.
if(NSQ_SANITIZE)
  set(NSQ_KDL_TIMEOUT 900)
else()
  set(NSQ_KDL_TIMEOUT 60)
endif()

# nsq_kdl_test(NAME ARGS...): one cross-check run against the nsq built here.
function(nsq_kdl_test name)
  add_test(NAME ${name}
           COMMAND ${NSQ_SYSTEM_PYTHON} ${NSQ_KDL_CROSSCHECK} ${ARGN} --nsq $<TARGET_FILE:nsq>)
  set_tests_properties(${name} PROPERTIES LABELS unit TIMEOUT ${NSQ_KDL_TIMEOUT})
endfunction()

# Needs no nsq binary: the script's own linear algebra, KDL's conventions on hand cases, the
# URDF -> KDL conversion against a plain-Python second method, PANDA.md section 6's values.
add_test(NAME crosscheck.kdl_self_test
         COMMAND ${NSQ_SYSTEM_PYTHON} ${NSQ_KDL_CROSSCHECK} --self-test)
set_tests_properties(crosscheck.kdl_self_test PROPERTIES LABELS unit TIMEOUT 60)

# Pose, Jacobian, A(q), g(q) at 50 seeded random configurations within the joint limits.
nsq_kdl_test(crosscheck.kdl_panda ${NSQ_PANDA_URDF} --ee panda_link8 --configs 50 --seed 1)
nsq_kdl_test(crosscheck.kdl_arm7 ${NSQ_ARM7_URDF} --ee tool --configs 50 --seed 2)

# With --point: also "point" and "nsq" (Q, sigma, directions, w, rank) for both projectors.
# arm7's point sits off the elbow axis (an offset along l4's y would lie on it: w = 0).
nsq_kdl_test(crosscheck.kdl_panda_point ${NSQ_PANDA_URDF} --ee panda_link8 --configs 25 --seed 3
             --point panda_link4 --offset 0,0.05,0)
nsq_kdl_test(crosscheck.kdl_arm7_point ${NSQ_ARM7_URDF} --ee tool --configs 25 --seed 4
             --point l4 --offset 0.06,0,0.1)

# Issue 15: the Panda with its hand, reduced to the chain to the flange (fingers locked at 0,
# the mimic finger with its master): g(q) and A(q) carry the hand, merged by KDL itself.
set(NSQ_HAND_DIR ${PROJECT_SOURCE_DIR}/tests/data/panda_hand)
nsq_kdl_test(crosscheck.kdl_panda_hand_mimic ${NSQ_HAND_DIR}/panda_hand_mimic.urdf
             --ee panda_link8 --configs 10 --seed 5 --point panda_link4 --offset 0,0.05,0)
nsq_kdl_test(crosscheck.kdl_panda_hand_massless_frames
             ${NSQ_HAND_DIR}/panda_hand_massless_frames.urdf --ee panda_link8 --configs 10 --seed 6)
# The two arms of assets/generate_arms.py.
nsq_kdl_test(crosscheck.kdl_iiwa14 ${PROJECT_SOURCE_DIR}/assets/iiwa14/iiwa14.urdf
             --ee iiwa_link_ee --configs 10 --seed 7 --point iiwa_link_4 --offset 0,0.1,0.05)
nsq_kdl_test(crosscheck.kdl_gen3 ${PROJECT_SOURCE_DIR}/assets/gen3/gen3.urdf
             --ee end_effector_link --configs 10 --seed 8 --point forearm_link --offset 0,-0.1,0.05)
