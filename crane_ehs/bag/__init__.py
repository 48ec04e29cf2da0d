"""rosbag2-compatible MCAP recording and reading (bytes on disk; no node code)."""
