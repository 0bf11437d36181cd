model M
  Pin p[2];
equation
  connect(p[1], p[2]);
end M;
