type Mode = enumeration(:);
