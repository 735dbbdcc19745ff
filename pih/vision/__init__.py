"""Corner detection in camera frames: the pinhole camera model, segmentation by threshold (morphology) or by a
learned net, and the rectangle fit both share."""
