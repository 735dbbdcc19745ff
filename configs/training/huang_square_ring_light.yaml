# The square stage's segmentation net (paper 000, III-B.1), trained on frames rendered with one imperfection of
# campaigns/huang_square_camera.yaml, variant "ring light" (its scenario key for key: the card ties the net to it),
# for campaigns/huang_square_camera_learned.yaml.
# `pih train configs/training/huang_square_ring_light.yaml` writes models/huang_square_ring_light/segnet.eqx and segnet.json.
# Needs the vision extra: pip install -e ".[vision]"
kind: segmentation
name: huang_square_ring_light
description: As huang_square, with ring light; encoder-decoder segmenting the key's top face (end camera) and the light through the keyway (bottom camera).
seed: 2024
scenario:                        # campaigns/huang_square_camera.yaml, variant "ring light"
  from: keyed_60mm_square
  geometry:
    lights: [{name: lamp, pos_mm: [100, -150, 600], dir: [-0.15, 0.25, -1.0]},
             {name: ring_light, type: spot, mount: carriage, room: false, pos_mm: [70.7, 70.7, 255],
              dir: [-52.3, -52.3, -200], cutoff_deg: 15, diffuse: 0.3, specular: 0.3, ambient: 0.0}]
out: huang_square_ring_light
frames:
  train_images: 200              # paper 000, III-B.1: 200 labelled images
  test_images: 30                # paper 000, III-B.1: "the 30 predicted images"
  cameras:                       # camera -> the class its frames label
    end_camera: key
    bottom_camera: aperture
  lights: [normal, low, intense, relatively_strong, relatively_low]  # paper 000: "varying light intensities"
  deflection_deg: [0.05, 90.0]   # as the campaign's starts, down to a key almost in
  near_share: 0.5                # not stated: half the bottom frames within 3 degrees (1.8 mm of arc), where the
  near_max_deg: 3.0              # fine stage reads the gap; a uniform draw would put 1 in 30 there
  press_n: 10.0                  # the key rests on the gear face as in the trials
net:
  channels: [16, 32, 64]         # not stated: a three-level encoder-decoder, small enough for 2 CPU cores
training:                        # paper 000, III-B.1, as stated
  learning_rate: 1.0e-4
  batch_size: 1
  epochs: 50
  momentum: 0.99
  weight_decay: 5.0e-5
reference:                       # paper 000, III-B.1: printed beside ours, never used
  loss: 0.038
  mean_iou: 0.947
