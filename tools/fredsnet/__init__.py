# SPDX-License-Identifier: Apache-2.0
"""PyTorch reference of FreDSNet for panonav: model, configurations, export."""
