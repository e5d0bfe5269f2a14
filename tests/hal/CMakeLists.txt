add_subdirectory(socketcan)  # codec, frame map, error frames, config keys: no CAN needed
