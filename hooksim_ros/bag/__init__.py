"""MCAP bags as rosbag2 writes them: schemas, writer, reader, recorder, player, tools."""
