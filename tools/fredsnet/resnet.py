# SPDX-License-Identifier: Apache-2.0
"""ResNet feature extractor in torchvision's layout and names, without fc/avgpool.

Written here so the tools do not depend on torchvision. Widths come from the panonav
configuration (stem_width, stage_planes), so the published ResNet-50 is one case.
"""

from typing import List

import torch.nn as nn

from .blocks import bn_names

BLOCKS_PER_STAGE = {"resnet18": [2, 2, 2, 2], "resnet34": [3, 4, 6, 3], "resnet50": [3, 4, 6, 3]}


def conv_bn_names(prefix: str, conv: str, bn: str) -> List[str]:
    return [prefix + conv + ".weight"] + bn_names(prefix + bn + ".")


class BasicBlock(nn.Module):
    expansion = 1

    def __init__(self, cin: int, planes: int, stride: int, downsample):
        super().__init__()
        self.conv1 = nn.Conv2d(cin, planes, 3, stride, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(planes)
        self.relu = nn.ReLU(inplace=True)
        self.conv2 = nn.Conv2d(planes, planes, 3, 1, 1, bias=False)
        self.bn2 = nn.BatchNorm2d(planes)
        self.downsample = downsample

    def forward(self, x):
        identity = x if self.downsample is None else self.downsample(x)
        out = self.relu(self.bn1(self.conv1(x)))
        out = self.bn2(self.conv2(out))
        return self.relu(out + identity)

    def used_names(self, prefix: str) -> List[str]:
        names = conv_bn_names(prefix, "conv1", "bn1") + conv_bn_names(prefix, "conv2", "bn2")
        if self.downsample is not None:
            names += conv_bn_names(prefix, "downsample.0", "downsample.1")
        return names


class Bottleneck(nn.Module):
    """torchvision's v1.5 bottleneck: the stride sits on the 3x3 conv."""
    expansion = 4

    def __init__(self, cin: int, planes: int, stride: int, downsample):
        super().__init__()
        self.conv1 = nn.Conv2d(cin, planes, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(planes)
        self.conv2 = nn.Conv2d(planes, planes, 3, stride, 1, bias=False)
        self.bn2 = nn.BatchNorm2d(planes)
        self.conv3 = nn.Conv2d(planes, planes * 4, 1, bias=False)
        self.bn3 = nn.BatchNorm2d(planes * 4)
        self.relu = nn.ReLU(inplace=True)
        self.downsample = downsample

    def forward(self, x):
        identity = x if self.downsample is None else self.downsample(x)
        out = self.relu(self.bn1(self.conv1(x)))
        out = self.relu(self.bn2(self.conv2(out)))
        out = self.bn3(self.conv3(out))
        return self.relu(out + identity)

    def used_names(self, prefix: str) -> List[str]:
        names = (conv_bn_names(prefix, "conv1", "bn1") + conv_bn_names(prefix, "conv2", "bn2")
                 + conv_bn_names(prefix, "conv3", "bn3"))
        if self.downsample is not None:
            names += conv_bn_names(prefix, "downsample.0", "downsample.1")
        return names


class ResNet(nn.Module):
    def __init__(self, backbone: str, stem_width: int, stage_planes: List[int]):
        super().__init__()
        block = Bottleneck if backbone == "resnet50" else BasicBlock
        self.conv1 = nn.Conv2d(3, stem_width, 7, 2, 3, bias=False)
        self.bn1 = nn.BatchNorm2d(stem_width)
        self.relu = nn.ReLU(inplace=True)
        self.maxpool = nn.MaxPool2d(3, 2, 1)
        cin = stem_width
        for i, (n, planes) in enumerate(zip(BLOCKS_PER_STAGE[backbone], stage_planes)):
            stride = 1 if i == 0 else 2
            cout = planes * block.expansion
            downsample = None
            if stride != 1 or cin != cout:
                downsample = nn.Sequential(nn.Conv2d(cin, cout, 1, stride, bias=False),
                                           nn.BatchNorm2d(cout))
            blocks = [block(cin, planes, stride, downsample)]
            blocks += [block(cout, planes, 1, None) for _ in range(n - 1)]
            setattr(self, "layer%d" % (i + 1), nn.Sequential(*blocks))
            cin = cout

    def forward(self, x):
        """Returns x1..x4 at 1/4, 1/8, 1/16, 1/32."""
        x = self.maxpool(self.relu(self.bn1(self.conv1(x))))
        x1 = self.layer1(x)
        x2 = self.layer2(x1)
        x3 = self.layer3(x2)
        x4 = self.layer4(x3)
        return x1, x2, x3, x4

    def used_names(self, prefix: str) -> List[str]:
        names = conv_bn_names(prefix, "conv1", "bn1")
        for s in range(1, 5):
            for b, blk in enumerate(getattr(self, "layer%d" % s)):
                names += blk.used_names("%slayer%d.%d." % (prefix, s, b))
        return names
