"""The configuration explorer after NI MAX: devices, FieldPoint remote systems, channel test panels."""
from labpanel.widgets.explorer.explorer import (POINT_MIME, ChannelTestPanel, ConfigurationExplorer, FieldPointAddressDialog,
                                       RemoteSystem, decode_point_mime)

__all__ = ["POINT_MIME", "ChannelTestPanel", "ConfigurationExplorer", "FieldPointAddressDialog", "RemoteSystem",
           "decode_point_mime"]
