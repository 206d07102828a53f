# generates tests/scenes/sky.exr: a 64x32 latitude-longitude map (float32 RGB)
import numpy as np, mitsuba as mi
mi.set_variant('scalar_rgb')
W, H = 64, 32
v = (np.arange(H) + 0.5) / H          # 0 = top (+Y), 1 = bottom
u = (np.arange(W) + 0.5) / W
theta = v * np.pi
img = np.zeros((H, W, 3), np.float32)
up = np.clip(np.cos(theta), 0, 1)[:, None]
horizon = np.array([0.9, 0.85, 0.8])
zenith = np.array([0.25, 0.4, 0.8])
ground = np.array([0.15, 0.12, 0.1])
sky = horizon * (1 - up[..., None]) + zenith * up[..., None]
img[:] = np.where((np.cos(theta) > 0)[:, None, None], sky, ground)
# a warm "sun" patch of 3x2 texels
img[8:10, 20:23] = [60.0, 50.0, 35.0]
import os
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'tests', 'scenes', 'sky.exr')
mi.Bitmap(img).write(out)
print('wrote', os.path.normpath(out))
