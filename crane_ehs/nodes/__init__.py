"""Thin rclpy node shells: parameters in, core call, message out. No equations here."""
