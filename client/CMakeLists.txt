# The clients of the skills, one library per role:
#   processes/  children this program starts and stops by pid (omniNames, serve)
#   reports/    a segmentation as JSON, as a report image, output files
#   cycle/      the one seam of a cycle's skill calls, and its in-process skills (no ORB)
#   sequencer/  the Sequencer, its scenarios, and the calls of the skills
#   hmi/        the web HMI: its HTTP server, its actions and its page
#   cli/        the `friend-vision` commands and their configuration file
add_subdirectory(processes)
add_subdirectory(reports)
add_subdirectory(cycle)
add_subdirectory(sequencer)
add_subdirectory(hmi)
add_subdirectory(cli)
