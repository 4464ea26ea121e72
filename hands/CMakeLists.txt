primgrasp_add_module(hands)
target_link_libraries(primgrasp_hands
  PUBLIC primgrasp::objects
  PRIVATE urdfdom::urdfdom_model)
# HandModel::barrett() looks in PRIMGRASP_HANDS_DIR (environment), then the source tree, then
# the install tree.
target_compile_definitions(primgrasp_hands PRIVATE
  PRIMGRASP_SOURCE_HANDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  PRIMGRASP_INSTALL_HANDS_DIR="${CMAKE_INSTALL_PREFIX}/${PRIMGRASP_INSTALL_DATADIR}/hands")
install(FILES panda.hand.json allegro.hand.json DESTINATION ${PRIMGRASP_INSTALL_DATADIR}/hands OPTIONAL)
install(DIRECTORY barrett gripper DESTINATION ${PRIMGRASP_INSTALL_DATADIR}/hands OPTIONAL
        FILES_MATCHING PATTERN "*.urdf" PATTERN "*.json" PATTERN "*.md")
