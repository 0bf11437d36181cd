model M
  model A
    model B
      Real x = 1;
    end B;
  end A;
  extends A;
  extends B;
end M;
