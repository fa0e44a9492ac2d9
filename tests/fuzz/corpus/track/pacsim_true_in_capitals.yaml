track:
  version: 1.0
  lanesFirstWithLastConnected: True
  start:
    position: [0.0, -7.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
  left:
  - position: [6.000, 0.000, 0.0]
    class: blue
  - position: [4.243, 4.243, 0.0]
    class: blue
  - position: [0.000, 6.000, 0.0]
    class: blue
  - position: [-4.243, 4.243, 0.0]
    class: blue
  - position: [-6.000, 0.000, 0.0]
    class: blue
  - position: [-4.243, -4.243, 0.0]
    class: blue
  - position: [-0.000, -6.000, 0.0]
    class: blue
  - position: [4.243, -4.243, 0.0]
    class: blue
  right:
  - position: [9.000, 0.000, 0.0]
    class: yellow
  - position: [6.364, 6.364, 0.0]
    class: yellow
  - position: [0.000, 9.000, 0.0]
    class: yellow
  - position: [-6.364, 6.364, 0.0]
    class: yellow
  - position: [-9.000, 0.000, 0.0]
    class: yellow
  - position: [-6.364, -6.364, 0.0]
    class: yellow
  - position: [-0.000, -9.000, 0.0]
    class: yellow
  - position: [6.364, -6.364, 0.0]
    class: yellow
  time_keeping:
  - position: [0.0, -6.0, 0.0]
  - position: [0.0, -9.0, 0.0]
